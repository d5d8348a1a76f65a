# The demo pipeline end to end, through the CLI as a user runs it (label integration).
mg_test(test_e2e_demo LABELS integration DEPS mg_core TIMEOUT 1500)
add_dependencies(test_e2e_demo motiongpt)
