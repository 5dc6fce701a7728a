# hx_export: a run's files in the formats other tools read: MCAP (hx_mcap, zstd-compressed chunks).
zstd_dep = dependency('libzstd')
hx_export = static_library('hx_export', 'hx_mcap.c', dependencies : zstd_dep)
hx_export_dep = declare_dependency(link_with : hx_export, include_directories : '.',
  dependencies : zstd_dep)
