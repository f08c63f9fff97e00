gdrag_add_part(imu
  SOURCES signal.cpp metawear_file.cpp sample_clock.cpp imu_record.cpp phase_detection.cpp
          samples_output.cpp strapdown.cpp lever_arm.cpp imu_pipeline.cpp capsule_profile.cpp drop_record.cpp launch_wrap.cpp synthetic_imu.cpp
          trajectory_alignment.cpp
  DEPENDS gdrag_io)
