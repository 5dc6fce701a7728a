# bash completion of hexsim: the subcommands, then each subcommand's options as its --help lists
# them, and files for the rest.
_hexsim() {
  local cur=${COMP_WORDS[COMP_CWORD]}
  if [ "$COMP_CWORD" -eq 1 ]; then
    COMPREPLY=($(compgen -W "$(hexsim --help 2>/dev/null | awk '/^commands:/ {on = 1; next} on && !NF {exit} on {print $1}') --help --version" -- "$cur"))
    return
  fi
  if [[ $cur == -* ]]; then
    COMPREPLY=($(compgen -W "$(hexsim "${COMP_WORDS[1]}" --help 2>/dev/null | grep -o -- '--[a-z][a-z-]*' | sort -u)" -- "$cur"))
    return
  fi
  COMPREPLY=($(compgen -f -- "$cur"))
}
complete -o filenames -F _hexsim hexsim
