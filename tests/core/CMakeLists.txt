# core: the message formatting every error goes through.
microcomp_add_test(NAME core_format SOURCES test_format.cpp LIBS microcomp::core LABELS unit)
# core: the process's memory setting (freed memory kept for reuse).
microcomp_add_test(NAME core_memory SOURCES test_memory.cpp LIBS microcomp::core LABELS unit)
