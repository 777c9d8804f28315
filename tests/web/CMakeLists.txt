# tests/web: the web page end to end against the production creepd.  One
# user journey (journey.js: a landscape job, the minimal sweep, a flux fit,
# a cancelled sweep, a failed and a missing job) runs in headless Chromium
# (Playwright) and in headless Firefox (Puppeteer), about half a minute
# each on 2 cores; a page left open, compressed in time, runs in Chromium,
# whose DevTools protocol measures its heap.  Screenshots of every page and
# plot stay in the build tree.
foreach(browser chromium firefox long-open)
  add_test(NAME web.${browser}
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/run_browser.py
                   $<TARGET_FILE:creepd> ${CREEPD_NODE_BIN}
                   ${CMAKE_CURRENT_BINARY_DIR}/screenshots/${browser} ${browser})
  set_tests_properties(web.${browser} PROPERTIES LABELS browser TIMEOUT 600)
endforeach()

# The plot builders on results that lack what a plot needs (node only).
add_test(NAME web.plots COMMAND ${CREEPD_node_PROGRAM} ${CMAKE_CURRENT_SOURCE_DIR}/test_plots.mjs)
set_tests_properties(web.plots PROPERTIES LABELS browser TIMEOUT 60)
