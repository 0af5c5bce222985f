# Used by scripts/sanitize: a sanitizer report's stacks on one line for the failure message of the
# test that produced it (CI shows the summary lines, not the report files).
# The access, then the first frames of each stack (8 of the access, 4 of the others; allocator
# and interceptor frames left out):
#   at: f0 [file:line] < f1 ...; freed by: ...; allocated by: ...; T1 created by: ...
# (a frame of a library without symbols is "? [lib+offset]").
/^(READ|WRITE) of size/ { access = $1 " of " $4 " B by thread " $NF; next }
/^[0-9a-f]+ is located/ { next }
/freed by thread/ { label = "freed by"; n = 0; next }
/previously allocated by thread/ { label = "allocated by"; n = 0; next }
/^Thread T[0-9]+ .*created by/ { label = $2 " created by"; n = 0; next }
# One frame into the stack under `label`: its function (or "?") and location; the first frames
# with no label yet are the access's.
function add_frame(function_name, loc) {
  if (label == "") label = "at"
  if (n >= (label == "at" ? 8 : 4)) return
  if (function_name ~ /^(__interceptor_|operator delete|operator new|__asan_|free$|malloc$)/) return
  if (length(function_name) > 90) function_name = substr(function_name, 1, 87) "..."
  if (!(label in out)) { order[++count] = label; out[label] = "" }
  out[label] = out[label] (n > 0 ? " < " : "") function_name (loc != "" ? " [" loc "]" : "")
  n++
}
# A frame without a function name (a library without symbols): its library and offset.
/^ +#[0-9]+ 0x[0-9a-f]+ +\(/ {
  loc = $0
  sub(/^[^(]*\(/, "", loc); sub(/\)$/, "", loc); sub(/.*\//, "", loc)
  add_frame("?", loc)
  next
}
/^ +#[0-9]+ 0x[0-9a-f]+ in / {
  line = $0
  sub(/^ +#[0-9]+ 0x[0-9a-f]+ in /, "", line)
  # "FUNC FILE:LINE:COL" or "FUNC (LIB+0xOFF)": keep the function and the file's base name
  loc = ""
  if (match(line, / [^ ]+:[0-9]+(:[0-9]+)?$/)) { loc = substr(line, RSTART + 1); line = substr(line, 1, RSTART - 1); sub(/.*\//, "", loc) }
  else if (match(line, / \([^)]*\)$/)) { loc = substr(line, RSTART + 2, RLENGTH - 3); line = substr(line, 1, RSTART - 1); sub(/.*\//, "", loc) }
  add_frame(line, loc)
  next
}
END {
  if (access != "") printf "%s; ", access
  for (i = 1; i <= count; i++) printf "%s%s: %s", (i > 1 ? "; " : ""), order[i], out[order[i]]
}
