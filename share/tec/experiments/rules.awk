# runs.sh's lines (STUDY LEVEL TARGET PREREQUISITES COMMAND) as make rules; STUDY_<study>
# lists each study's targets; level-9 lines (figures) also depend on the table (-v table=).
# `$` is doubled so that make passes commands through unchanged.
BEGIN { FS = "\t" }
NF != 6 { printf "runs.sh line %d has %d fields, not 6\n", NR, NF > "/dev/stderr"; exit 65 }
{
  cmd = $5
  gsub(/\$/, "$$", cmd)
  dir = $3
  sub(/\/[^\/]*$/, "", dir)
  deps = $4
  if ($2 >= 9 && table != "") deps = deps " " table  # figures: redrawn when a definition changed
  printf "STUDY_%s += %s\n%s: %s\n\t@mkdir -p %s\n\t%s\n\n", $1, $3, $3, deps, dir, cmd
}
