gdrag_add_test(imu
  SOURCES metawear_file_test.cpp metabase_export_test.cpp sample_clock_test.cpp round_trip_test.cpp alignment_test.cpp
          imu_cli_test.cpp
  DEPENDS gdrag_imu)
