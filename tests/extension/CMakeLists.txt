# Extensions defined outside include/: each model is one header here (a contact-law slot, a
# collision operator, a coupling scheme, ...), each checked by a test_*.cpp in this folder. New
# test files are picked up by the glob (re-run cmake after adding one).
file(GLOB _extension_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
lbdem_add_test(extension_tests SOURCES ${_extension_tests})
