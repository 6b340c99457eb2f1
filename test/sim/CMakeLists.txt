terrastat_add_test(sim_tests SOURCES replay_test.cpp sequence_file_test.cpp
                   LIBS terrastat_sim LABELS sim TIMEOUT 600)
