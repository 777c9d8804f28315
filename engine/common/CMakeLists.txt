# Shared pieces of every engine: error records, spec reading and presets,
# directory-tree removal, the kind interface.
add_library(cr_common STATIC cr_error.c spec_reader.c presets.c result_format.c
            file_tree.c settings.c)
target_include_directories(cr_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(cr_common PUBLIC PkgConfig::JANSSON m)
