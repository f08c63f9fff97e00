# The `gdrag` executable: main.cpp plus one NAME_command.cpp per subcommand (see
# gdrag_generate_command_registry). Commands link whichever parts exist.
file(GLOB command_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_command.cpp)
list(SORT command_sources)
gdrag_generate_command_registry(${CMAKE_BINARY_DIR}/generated/gdrag/cli/command_registry.hpp ${command_sources})

set(part_libraries "")
foreach(part core io dem scenario analysis campaign calibration cg imu vision)
  if(TARGET gdrag_${part})
    list(APPEND part_libraries gdrag_${part})
  endif()
endforeach()

add_library(gdrag_cli STATIC ${command_sources} cli_support.cpp impact_report.cpp)
target_include_directories(gdrag_cli PUBLIC ${PROJECT_SOURCE_DIR}/src ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(gdrag_cli PUBLIC ${part_libraries} CLI11::CLI11)

add_executable(gdrag main.cpp)
target_link_libraries(gdrag PRIVATE gdrag_cli)
install(TARGETS gdrag)
