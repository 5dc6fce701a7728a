# hx_yaml: the YAML layer every reader of the project's files uses: a tree with the source
# and line of every node (hx_ytree, hx_yparse), `base:` chains and KEY=VALUE settings laid
# over it (hx_yoverlay), the tree written back (hx_yemit), and the table-driven reader of
# mappings into C structs (hx_yschema). Messages are "FILE:LINE: KEY: message".
hx_yaml = static_library('hx_yaml', 'hx_ytree.c', 'hx_yparse.c', 'hx_yoverlay.c', 'hx_yemit.c',
  'hx_yschema.c', dependencies : [hx_kin_dep, fyaml_dep])
hx_yaml_dep = declare_dependency(link_with : hx_yaml, include_directories : '.',
  dependencies : [hx_kin_dep, fyaml_dep])
