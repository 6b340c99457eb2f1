terrastat_add_test(sim_tests SOURCES replay_test.cpp replay_stanley_test.cpp sequence_file_test.cpp
                   wire_hdl64e_test.cpp
                   LIBS terrastat_sim LABELS sim TIMEOUT 600)
# The world simulator, its ground truth and the small versions of the reproduction.
terrastat_add_test(sim_world_tests SOURCES world_test.cpp ground_truth_test.cpp
                   detector_experiment_test.cpp LIBS terrastat_repro LABELS sim TIMEOUT 300)
