# hx_ident: identification: compound-pendulum inertia, geometry fitted to mass-property tables.
hx_ident = static_library('hx_ident', 'hx_pendulum.c', 'hx_fit.c', dependencies : hx_kin_dep)
hx_ident_dep = declare_dependency(link_with : hx_ident, include_directories : '.',
  dependencies : hx_kin_dep)
