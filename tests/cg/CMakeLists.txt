gdrag_add_test(cg
  SOURCES kernel_test.cpp fields_test.cpp cavity_test.cpp cg_cli_test.cpp
  DEPENDS gdrag_cg)
