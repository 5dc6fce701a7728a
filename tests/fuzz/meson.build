# libFuzzer targets (only with -Dfuzz=true, which needs clang: see the top-level meson.build).
# Each is a test of the `fuzz` suite that fuzzes for fuzz_seconds from its seed corpus and fails
# on any crash, leak or sanitizer report (tests/fuzz/run.sh; docs/security.md, "Fuzzing").
fuzz_seconds = '30'
fuzz_run = find_program('run.sh')
fuzz_link = ['-fsanitize=fuzzer']
src_root = meson.project_source_root()

fuzz_flatten = executable('fuzz_flatten', 'fuzz_flatten.c', dependencies : hx_scen_dep)
fuzz_scenario = executable('fuzz_scenario', 'fuzz_scenario.c', dependencies : hx_scen_dep,
  link_args : fuzz_link)

# seeds: the shipped scenarios flattened at each run, plus the files as they are, the bad ones
# and the committed regression inputs (read only; new inputs go to a temporary directory)
test('fuzz_scenario', fuzz_run, suite : 'fuzz', is_parallel : false, timeout : 300,
  args : [fuzz_scenario.full_path(), fuzz_seconds, meson.current_build_dir() / 'crashes-scenario',
          '--dict', files('scenario.dict'),
          '--flatten', fuzz_flatten.full_path(), src_root / 'scenarios', '--',
          src_root / 'tests' / 'fuzz' / 'corpus' / 'scenario', src_root / 'scenarios',
          src_root / 'tests' / 'bad'],
  depends : [fuzz_scenario, fuzz_flatten], workdir : src_root)
