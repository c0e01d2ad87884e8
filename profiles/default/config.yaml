# Runtime settings (science settings live in config.yaml).
cores: 2
rerun-incomplete: true
# Reruns follow the stage versions the rules carry as params (fricjam.versions), not the text
# of a rule's command: a new option in a shell line (pack's --threads) reruns nothing.
rerun-triggers: [mtime, params, input, software-env]
keep-going: true
printshellcmds: false
latency-wait: 5
# The greedy job selector: the default ILP one built and solved a PuLP/CBC problem at every
# round and took two thirds of the main process's CPU (py-spy; benchmarks/RESULTS.md §20),
# for a choice that priorities and 2 cores already make.
scheduler: greedy
# Snakemake reruns its whole selection round one timespan after every round that ended with jobs
# still waiting, and each such rerun ends the same way while packings queue: so every job event
# adds one more periodic round, and with the default 100/1s they grew to 130 rounds a second
# (benchmarks/RESULTS.md §23). The limit below never binds here (at most 10 000 job starts a
# minute); its timespan is that period. The Snakefile's onsuccess / onerror cancel the timers
# left when the workflow ends, so snakemake still exits with its last job.
max-jobs-per-timespan: "10000/60s"
