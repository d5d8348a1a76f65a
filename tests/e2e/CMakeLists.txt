# The demo pipeline end to end, through the CLI as a user runs it (label integration).
# The demo is the longest case by far: started first, the other suites run beside it.
mg_test(test_e2e_demo LABELS integration DEPS mg_core yaml-cpp TIMEOUT 3000 COST 100000)
add_dependencies(test_e2e_demo motiongpt)
