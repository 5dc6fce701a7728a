# The model and controller libraries: pure C, no DDS. One folder and one static library per
# layer, each exporting a dependency that carries the layers below it, so a test links only
# what it exercises; hxcommon_dep carries them all. Layers, bottom up:
#   install (version, files) beside them all; kin -> model -> signal -> laws -> scenario -> sim -> ctl -> cosim -> study; ident on kin.
foreach layer : ['install', 'kin', 'model', 'signal', 'laws', 'scenario', 'sim', 'ctl', 'cosim', 'ident',
                 'study']
  subdir(layer)
endforeach

hxcommon_dep = declare_dependency(dependencies : [hx_study_dep, hx_ident_dep])
