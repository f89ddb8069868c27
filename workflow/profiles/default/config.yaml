# Execution settings (science settings live in config/).  Used automatically.
printshellcmds: true
rerun-incomplete: true
keep-going: false
show-failed-logs: true
latency-wait: 10
