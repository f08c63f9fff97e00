gdrag_add_test(io SOURCES csv_test.cpp config_test.cpp config_override_test.cpp trajectory_test.cpp snapshot_test.cpp DEPENDS gdrag_io)
