target_sources(aerosens_core PRIVATE config_node.cc option_problem.cc)
