# Shared pieces of every engine: error records, spec reading and presets,
# directory-tree removal, the kind interface, the nearest-name suggestions of
# unknown fields and flags, SHA-256 (the daemon's spec hashes and checksums;
# creepctl checks downloads with it), the server settings engines read,
# checked numbers from the fields of a line of text.
add_library(cr_common STATIC cr_error.c spec_reader.c presets.c result_format.c suggest.c
            file_tree.c sha256.c settings.c text_number.c)
target_include_directories(cr_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(cr_common PUBLIC PkgConfig::JANSSON m)
