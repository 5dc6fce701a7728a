# IDL types, compiled by idlc into the build directory.
hexsim_idl_src = custom_target('hexsim_idl',
  input : 'hexsim.idl',
  output : ['hexsim.c', 'hexsim.h'],
  command : [idlc, '-Wno-implicit-extensibility', '-o', '@OUTDIR@', '@INPUT@'])

hexsim_idl = static_library('hexsim_idl', hexsim_idl_src,
  dependencies : dds_dep)
hexsim_idl_dep = declare_dependency(link_with : hexsim_idl, sources : hexsim_idl_src[1],
  include_directories : include_directories('.'), dependencies : dds_dep)
