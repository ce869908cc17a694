# The web UI in headless Chromium against the real `mpseq serve` (ui_test.mjs). Needs
# tests/browser/setup.sh (Debian's chromium, playwright-core); exits 77 (skipped) without them.
if(TARGET mpseq)
  add_test(NAME browser_ui COMMAND node ${CMAKE_CURRENT_SOURCE_DIR}/ui_test.mjs $<TARGET_FILE:mpseq>
           WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  set_tests_properties(browser_ui PROPERTIES LABELS browser TIMEOUT 400 SKIP_RETURN_CODE 77 RUN_SERIAL TRUE)
endif()
