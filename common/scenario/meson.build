# hx_scen: a run described as data: the scenario file, its bases and settings, checked.
hx_scen = static_library('hx_scen', 'hx_scenario.c',
  dependencies : [hx_model_dep, hx_laws_dep, fyaml_dep])
hx_scen_dep = declare_dependency(link_with : hx_scen, include_directories : '.',
  dependencies : [hx_model_dep, hx_laws_dep, fyaml_dep])
