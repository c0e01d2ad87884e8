# Runtime settings (science settings live in config.yaml).
cores: 2
rerun-incomplete: true
keep-going: true
printshellcmds: false
latency-wait: 5
