# The model and controller libraries: pure C, no DDS. One folder and one static library per
# layer, each exporting a dependency that carries the layers below it, so a test links only
# what it exercises; hxcommon_dep carries them all. Layers, bottom up:
#   kin -> model -> signal -> laws -> yaml -> scenario -> sim -> ctl -> cosim -> study; ident on kin;
#   install (version, commit, where files are) below sim, export (MCAP) on its own; fmt (numbers
#   as text, printf's "%.17g" made fast) at the very bottom, below sim.
foreach layer : ['fmt', 'install', 'kin', 'model', 'signal', 'laws', 'yaml', 'scenario', 'sim',
                 'ctl', 'cosim', 'ident', 'study', 'export']
  subdir(layer)
endforeach

hxcommon_dep = declare_dependency(dependencies : [hx_study_dep, hx_ident_dep, hx_export_dep])
