# core: the message formatting every error goes through.
microcomp_add_test(NAME core_format SOURCES test_format.cpp LIBS microcomp::core LABELS unit)
