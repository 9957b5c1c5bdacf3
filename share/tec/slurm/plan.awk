# The jobs of a sweep on Slurm, from its runs table (runs.sh's six fields), the targets that
# already exist and the resources table. Read by submit.sh; writes one file per job array
# (OUTDIR/job-NNN.tsv: TASK, then the run's six fields) and prints one line per array:
#
#   JOB  TASKS  CLASS  CPUS  MEM_MB  TIME_MIN  EXCLUSIVE  DEPS  LINES  ESTIMATED_S
#
# DEPS are "JOB:TASK" of the tasks whose outputs the array's lines read (none: "-"); submit.sh
# turns them into afterok:JOBID_TASK. Arrays follow the run graph, not levels: lines go into the
# same array only when they are of one class and wait for the same tasks, so a run waits for
# what makes its inputs and for nothing else. Lines no other line reads (leaves) are packed
# several to a task up to PACK seconds of estimated work; a line others read has a task of its
# own, so a failed run cancels only what depends on it. The collector's lines (level 9) are
# not planned here.
#
# Variables: outdir, pack (s), mem_margin, time_margin, min_time (min), max_array, cpus_override,
# class_cpus / class_mem / class_time ("class=value,..." overrides).
BEGIN { FS = OFS = "\t" }

# resources.tsv: class cpus mem_base mem_per_mpoint mem_per_mpoint_mode time_base time_per_mpoint time_per_mpoint_mode
FILENAME == ARGV[1] {
  if ($0 ~ /^#/ || NF < 8) next
  known[$1] = 1
  r_cpus[$1] = $2; r_mb0[$1] = $3; r_mb1[$1] = $4; r_mbk[$1] = $5; r_t0[$1] = $6; r_t1[$1] = $7; r_tk[$1] = $8
  next
}
# The targets already there.
FILENAME == ARGV[2] { exists[$0] = 1; next }

# The runs table.
NF != 6 { printf "plan: %s line %d has %d fields, not 6\n", FILENAME, FNR, NF > "/dev/stderr"; bad = 1; exit 65 }
$2 >= 9 { next }
{
  n = ++lines
  study[n] = $1; level[n] = $2; target[n] = $3; prereq[n] = $4; command[n] = $5; points[n] = $6
  line[n] = $0
  produced_by[$3] = n
}

function option_value(cmd, name,    i, w, k) {
  k = split(cmd, w, " ")
  for (i = 1; i < k; ++i) if (w[i] == name) return w[i + 1] + 0
  return 0
}
function tool_of(cmd,    w) {
  split(cmd, w, " ")
  sub(/.*\//, "", w[1])
  sub(/^tec-/, "", w[1])
  return w[1]
}
function ceil(x) { return x == int(x) ? x : int(x) + 1 }
function override(list, class,    i, k, kv, p) {
  k = split(list, kv, ",")
  for (i = 1; i <= k; ++i) {
    split(kv[i], p, "=")
    if (p[1] == class) return p[2]
  }
  return ""
}
# Estimated peak memory (MB) and time (s) of a line, from its tool's row ("other" when the
# table has none); a Laplacian with --eigs K needs the eigensolve's too.
function estimate(i,    c, mp, k, e) {
  c = tool_of(command[i])
  mp = points[i] / 1e6
  k = option_value(command[i], "-k")
  if (c == "laplace") k = option_value(command[i], "--eigs")
  if (!(c in known)) c = "other"
  if (c == "laplace" && k > 0 && ("eigs" in known)) {
    est_mb = r_mb0[c] + r_mb1[c] * mp
    e = r_mb0["eigs"] + r_mb1["eigs"] * mp + r_mbk["eigs"] * mp * k
    if (e > est_mb) est_mb = e
    est_s = r_t0[c] + r_t1[c] * mp + r_t0["eigs"] + r_t1["eigs"] * mp + r_tk["eigs"] * mp * k
  } else {
    est_mb = r_mb0[c] + r_mb1[c] * mp + r_mbk[c] * mp * (c == "eigs" ? k : 0)
    est_s = r_t0[c] + r_t1[c] * mp + r_tk[c] * mp * (c == "eigs" ? k : 0)
  }
  # A coverage run's time grows with its steps (the table is from 200-step runs).
  if (c == "cover" && option_value(command[i], "--steps") > 0) est_s *= option_value(command[i], "--steps") / 200
  if (est_s < 0.5) est_s = 0.5
  return c
}

END {
  if (bad) exit 65
  if (!("other" in known)) { print "plan: the resources table has no 'other' row" > "/dev/stderr"; exit 65 }
  # Which lines are read by another missing line (not leaves).
  for (i = 1; i <= lines; ++i) {
    if (target[i] in exists) continue
    k = split(prereq[i], p, " ")
    for (j = 1; j <= k; ++j) if ((p[j] in produced_by) && !(p[j] in exists)) read_by_other[produced_by[p[j]]] = 1
  }
  jobs = 0
  # In level order: a line's producers are planned before it.
  for (lv = 0; lv < 9; ++lv) {
    for (i = 1; i <= lines; ++i) {
      if (level[i] != lv || (target[i] in exists)) continue
      cls = estimate(i)
      mem_mb[i] = est_mb; time_s[i] = est_s; class[i] = cls
      # The tasks this line waits for.
      deps = ""
      k = split(prereq[i], p, " ")
      ndep = 0
      delete seen
      for (j = 1; j <= k; ++j) {
        if (!(p[j] in produced_by) || (p[j] in exists)) continue
        pi = produced_by[p[j]]
        ref = job_of[pi] ":" task_of[pi]
        if (!(ref in seen)) { seen[ref] = 1; dlist[++ndep] = ref }
      }
      # Sorted, so the same set gives the same key.
      for (a = 2; a <= ndep; ++a) { v = dlist[a]; for (b = a - 1; b >= 1 && dlist[b] > v; --b) dlist[b + 1] = dlist[b]; dlist[b + 1] = v }
      for (a = 1; a <= ndep; ++a) deps = deps (a > 1 ? "," : "") dlist[a]
      if (deps == "") deps = "-"
      excl = study[i] == "timing" ? "yes" : "no"
      key = cls SUBSEP deps SUBSEP excl SUBSEP lv
      if (!(key in job_key) || tasks[job_key[key]] >= max_array) {
        job_key[key] = ++jobs
        j_class[jobs] = cls; j_deps[jobs] = deps; j_excl[jobs] = excl; tasks[jobs] = 0; j_lines[jobs] = 0
        j_mem[jobs] = 0; j_time[jobs] = 0
      }
      J = job_key[key]
      leaf = !(i in read_by_other)
      # A leaf joins the job's open packed task while it stays under PACK seconds.
      if (leaf && open_task[J] > 0 && open_s[J] + est_s <= pack) {
        T = open_task[J]
        open_s[J] += est_s
      } else {
        T = ++tasks[J]
        task_s[J, T] = 0
        if (leaf) { open_task[J] = T; open_s[J] = est_s } else open_task[J] = 0
      }
      task_s[J, T] += est_s
      job_of[i] = J; task_of[i] = T
      ++j_lines[J]
      j_est[J] += est_s
      if (est_mb > j_mem[J]) j_mem[J] = est_mb
      if (task_s[J, T] > j_time[J]) j_time[J] = task_s[J, T]
      printf "%d\t%s\n", T, line[i] > sprintf("%s/job-%03d.tsv", outdir, J)
    }
  }
  for (J = 1; J <= jobs; ++J) {
    close(sprintf("%s/job-%03d.tsv", outdir, J))
    c = j_class[J]
    cpus = cpus_override != "" ? cpus_override : (c in r_cpus ? r_cpus[c] : 1)
    if (override(class_cpus, c) != "") cpus = override(class_cpus, c)
    mem = ceil(j_mem[J] * mem_margin / 64) * 64
    if (mem < 256) mem = 256
    if (override(class_mem, c) != "") mem = override(class_mem, c)
    minutes = ceil(j_time[J] * time_margin / 60)
    if (minutes < min_time) minutes = min_time
    if (override(class_time, c) != "") minutes = override(class_time, c)
    printf "%d\t%d\t%s\t%d\t%d\t%d\t%s\t%s\t%d\t%.0f\n", J, tasks[J], c, cpus, mem, minutes, j_excl[J], j_deps[J], j_lines[J], j_est[J]
  }
}
