# runs.sh's lines (STUDY LEVEL TARGET PREREQUISITES COMMAND) as make rules; STUDY_<study>
# lists each study's targets. `$` is doubled so that make passes commands through unchanged.
BEGIN { FS = "\t" }
NF != 5 { printf "runs.sh line %d has %d fields, not 5\n", NR, NF > "/dev/stderr"; exit 65 }
{
  cmd = $5
  gsub(/\$/, "$$", cmd)
  dir = $3
  sub(/\/[^\/]*$/, "", dir)
  printf "STUDY_%s += %s\n%s: %s\n\t@mkdir -p %s\n\t%s\n\n", $1, $3, $3, $4, dir, cmd
}
