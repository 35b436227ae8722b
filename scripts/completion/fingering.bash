# Bash completion for fingering (installed as <prefix>/share/bash-completion/completions/fingering).
# Subcommands and flags are read from `fingering [SUBCOMMAND ...] --help` when completing, so the
# completion follows the executable it completes; file names are completed everywhere else.
# The names under "Subcommands:" of a --help text (CLI11's layout), one a line.
_fingering_subcommands() {
  awk 'tolower($0) ~ /^subcommands:/ { on = 1; next } on && /^  [a-z]/ { print $1 } on && /^$/ { on = 0 }'
}

_fingering() {
  local cur prev words cword
  _init_completion 2>/dev/null || {
    cur="${COMP_WORDS[COMP_CWORD]}"
    words=("${COMP_WORDS[@]}")
    cword=$COMP_CWORD
  }
  local bin="${words[0]}" path=() w help i
  # The subcommand path typed so far (words before the cursor that are not flags or values).
  for ((i = 1; i < cword; i++)); do
    w="${words[i]}"
    [[ "$w" == -* ]] && break
    help=$("$bin" "${path[@]}" --help 2>/dev/null) || break
    if _fingering_subcommands <<<"$help" | grep -qxF -- "$w"; then
      path+=("$w")
    else
      break
    fi
  done
  help=$("$bin" "${path[@]}" --help 2>/dev/null) || return 0
  if [[ "$cur" == -* ]]; then
    COMPREPLY=($(compgen -W "$(grep -oE -- '--[a-z0-9][a-z0-9-]*' <<<"$help" | sort -u)" -- "$cur"))
    return 0
  fi
  local subs
  subs=$(_fingering_subcommands <<<"$help")
  if [[ -n "$subs" && ${#path[@]} -eq $((cword - 1)) ]]; then
    COMPREPLY=($(compgen -W "$subs" -- "$cur"))
    return 0
  fi
  COMPREPLY=($(compgen -f -- "$cur"))
}
complete -o filenames -F _fingering fingering
