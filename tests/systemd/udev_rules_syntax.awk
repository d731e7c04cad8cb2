# usage: awk -f udev_rules_syntax.awk FILE.rules   (one file: a LABEL counts within its own file)
# A checker of udev rule syntax as udev(7) of systemd 252 (Debian 12) reads it, for machines
# without `udevadm verify` (systemd >= 253; Debian 12's udev has no way to check a rules file
# without running it on a device). Each rule (a line; a trailing backslash continues it) is
# comma-separated KEY[{ATTR}] OPERATOR "VALUE" entries. Checked: every key is one udev knows;
# the ones that need an {ATTR} have one and the others none; the operator is one the key takes
# (a match key only == and !=, OWNER/GROUP/MODE only = and :=, LABEL and GOTO only =, ...);
# every value is in double quotes, closed; entries are separated by one comma; MODE is octal;
# every GOTO has its LABEL in the file. Prints FILE:LINE: what is wrong, for each fault; exits 1
# if there was one (0 otherwise). Stricter than udev where udev only warns (a missing comma,
# `GROUP+=`): a rule udev would read differently from what it says is a broken rule here.
function fault(msg) {
  printf "%s:%d: %s\n", FILENAME, start_line, msg
  faults++
}
# The operators a key takes and whether it needs an attribute: "need", "none" or "optional".
function key_ops(k) {
  if (k ~ /^(ACTION|DEVPATH|KERNEL|KERNELS|SUBSYSTEM|SUBSYSTEMS|DRIVER|DRIVERS|TAGS|RESULT)$/) return "== !="
  if (k ~ /^(ATTRS|CONST|TEST)$/) return "== !="
  if (k ~ /^(ATTR|SYSCTL)$/) return "== != = :="
  if (k == "ENV") return "== != = +="
  if (k == "NAME") return "== != = :="
  if (k ~ /^(SYMLINK|TAG)$/) return "== != = += -= :="
  if (k == "PROGRAM") return "== != ="
  if (k == "IMPORT") return "== != = +="
  if (k ~ /^(OWNER|GROUP|MODE)$/) return "= :="
  if (k ~ /^(SECLABEL|RUN|OPTIONS)$/) return "= += :="
  if (k ~ /^(LABEL|GOTO)$/) return "="
  return ""
}
function key_attr(k) {
  if (k ~ /^(ATTR|ATTRS|CONST|ENV|SYSCTL|SECLABEL|IMPORT)$/) return "need"
  if (k ~ /^(TEST|RUN)$/) return "optional"
  return "none"
}
function check_rule(rule,    rest, key, attr, op, value, ops, need, n, c, i, closed) {
  rest = rule
  n = 0
  while (1) {
    sub(/^[ \t]+/, "", rest)
    if (rest == "") {
      if (n > 0) fault("a comma with no entry after it")
      break
    }
    n++
    # KEY
    if (!match(rest, /^[A-Za-z_]+/)) { fault("expected a KEY at: " rest); return }
    key = substr(rest, 1, RLENGTH)
    rest = substr(rest, RLENGTH + 1)
    ops = key_ops(key)
    if (ops == "") { fault("unknown key '" key "'"); return }
    # {ATTR}
    attr = ""
    if (substr(rest, 1, 1) == "{") {
      i = index(rest, "}")
      if (i == 0) { fault(key "{ without its }"); return }
      attr = substr(rest, 2, i - 2)
      rest = substr(rest, i + 1)
      if (attr == "") { fault(key "{} with an empty attribute"); return }
    }
    need = key_attr(key)
    if (need == "need" && attr == "") fault(key " needs an attribute: " key "{...}")
    if (need == "none" && attr != "") fault(key " takes no attribute: " key "{" attr "}")
    # OPERATOR
    sub(/^[ \t]+/, "", rest)
    op = ""
    c = substr(rest, 1, 2)
    if (c == "==" || c == "!=" || c == "+=" || c == "-=" || c == ":=") op = c
    else if (substr(rest, 1, 1) == "=") op = "="
    if (op == "") { fault("no operator after " key (attr != "" ? "{" attr "}" : "")); return }
    rest = substr(rest, length(op) + 1)
    if (index(" " ops " ", " " op " ") == 0) fault(key " does not take '" op "' (it takes " ops ")")
    # "VALUE" (e"..." for C escapes; \" inside does not close it)
    sub(/^[ \t]+/, "", rest)
    if (substr(rest, 1, 2) == "e\"") rest = substr(rest, 2)
    if (substr(rest, 1, 1) != "\"") { fault("the value of " key " is not in double quotes"); return }
    value = ""
    closed = 0
    for (i = 2; i <= length(rest); i++) {
      c = substr(rest, i, 1)
      if (c == "\\" && i < length(rest)) { value = value c substr(rest, i + 1, 1); i++; continue }
      if (c == "\"") { closed = 1; break }
      value = value c
    }
    if (!closed) { fault("the value of " key " has no closing quote"); return }
    rest = substr(rest, i + 1)
    if (key == "MODE" && value !~ /^[0-7][0-7][0-7][0-7]?$/ && value !~ /[$%]/) fault("MODE \"" value "\" is not an octal mode")
    if ((key == "GROUP" || key == "OWNER" || key == "LABEL" || key == "GOTO") && value == "") fault(key " is empty")
    if (key == "LABEL") labels[value] = 1
    if (key == "GOTO") { gotos[value] = FILENAME ":" start_line }
    # , or the end
    sub(/^[ \t]+/, "", rest)
    if (rest == "") break
    if (substr(rest, 1, 1) != ",") { fault("expected a comma before: " rest); return }
    rest = substr(rest, 2)
  }
}
{
  line = $0
  if (pending == "") start_line = FNR
  if (line ~ /\\$/) { pending = pending substr(line, 1, length(line) - 1); next }
  line = pending line
  pending = ""
  if (line ~ /^[ \t]*(#.*)?$/) next
  rules++
  check_rule(line)
}
END {
  for (g in gotos)
    if (!(g in labels)) { printf "%s: GOTO=\"%s\" has no LABEL=\"%s\"\n", gotos[g], g, g; faults++ }
  if (pending != "") { printf "%s: the last line ends in a backslash\n", FILENAME; faults++ }
  exit (faults > 0) ? 1 : 0
}
