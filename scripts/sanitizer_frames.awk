# Used by scripts/sanitize: a sanitizer report's stacks on one line for the failure message of the
# test that produced it (CI shows the summary lines, not the report files).
# The first frames of each stack (allocator and interceptor frames left out):
#   use: f0 (file:line) < f1 ...; freed by: ...; allocated by: ...
/^(READ|WRITE) of size/ || /^[0-9a-f]+ is located/ { next }
/freed by thread/ { label = "freed by"; n = 0; next }
/previously allocated by thread/ { label = "allocated by"; n = 0; next }
/^ +#[0-9]+ 0x[0-9a-f]+ in / {
  if (label == "") label = "at"
  if (n >= 5) next
  line = $0
  sub(/^ +#[0-9]+ 0x[0-9a-f]+ in /, "", line)
  # "FUNC FILE:LINE:COL" or "FUNC (LIB+0xOFF)": keep the function and the file's base name
  loc = ""
  if (match(line, / [^ ]+:[0-9]+(:[0-9]+)?$/)) { loc = substr(line, RSTART + 1); line = substr(line, 1, RSTART - 1); sub(/.*\//, "", loc) }
  else if (match(line, / \([^)]*\)$/)) { loc = substr(line, RSTART + 2, RLENGTH - 3); line = substr(line, 1, RSTART - 1); sub(/.*\//, "", loc) }
  if (line ~ /^(__interceptor_|operator delete|operator new|__asan_|free$|malloc$)/) next
  if (length(line) > 90) line = substr(line, 1, 87) "..."
  if (!(label in out)) { order[++count] = label; out[label] = "" }
  out[label] = out[label] (n > 0 ? " < " : "") line (loc != "" ? " [" loc "]" : "")
  n++
  next
}
/^$/ { }
END { for (i = 1; i <= count; i++) printf "%s%s: %s", (i > 1 ? "; " : ""), order[i], out[order[i]] }
