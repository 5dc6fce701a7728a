# hx_scen: a run described as data: the scenario's tables and checks over the YAML layer.
hx_scen = static_library('hx_scen', 'hx_scenario.c',
  dependencies : [hx_model_dep, hx_laws_dep, hx_yaml_dep])
hx_scen_dep = declare_dependency(link_with : hx_scen, include_directories : '.',
  dependencies : [hx_model_dep, hx_laws_dep, hx_yaml_dep])
