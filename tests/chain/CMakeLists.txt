gdrag_add_test(chain
  SOURCES launch_wrap_test.cpp experiment_chain_test.cpp
  DEPENDS gdrag_imu gdrag_analysis)
