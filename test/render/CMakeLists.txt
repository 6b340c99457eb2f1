terrastat_add_test(render_tests SOURCES map_render_test.cpp figure_test.cpp LIBS terrastat_render PkgConfig::LIBPNG LABELS render)
