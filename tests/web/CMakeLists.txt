# tests/web: the web page end to end in headless Chromium (Playwright),
# against the production creepd with a landscape job, the minimal sweep, a
# flux fit and a cancelled sweep (about half a minute on 2 cores).
# Screenshots of every page and plot stay in the build tree.
add_test(NAME web.browser
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/run_browser.py
                 $<TARGET_FILE:creepd> ${CREEPD_NODE_BIN}
                 ${CMAKE_CURRENT_BINARY_DIR}/screenshots)
set_tests_properties(web.browser PROPERTIES LABELS browser TIMEOUT 600)

# The plot builders on results that lack what a plot needs (node only).
add_test(NAME web.plots COMMAND ${CREEPD_node_PROGRAM} ${CMAKE_CURRENT_SOURCE_DIR}/test_plots.mjs)
set_tests_properties(web.plots PROPERTIES LABELS browser TIMEOUT 60)
