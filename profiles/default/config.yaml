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
