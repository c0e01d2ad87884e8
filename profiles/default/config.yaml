# Runtime settings (science settings live in config.yaml).
cores: 2
rerun-incomplete: true
# Reruns follow the stage versions the rules carry as params (fricjam.versions), not the text
# of a rule's command: a new option in a shell line (pack's --threads) reruns nothing.
rerun-triggers: [mtime, params, input, software-env]
keep-going: true
printshellcmds: false
latency-wait: 5
