file(GLOB TERRASTAT_TRAV_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
list(FILTER TERRASTAT_TRAV_TESTS EXCLUDE REGEX "trav_render_test\\.cpp$")
terrastat_add_test(trav_tests SOURCES ${TERRASTAT_TRAV_TESTS} LIBS terrastat_core LABELS trav)
# The renderers live in tools/ (terrastat_render); their test links that library.
terrastat_add_test(trav_render_tests SOURCES trav_render_test.cpp
                   LIBS terrastat_render terrastat_core LABELS trav)
