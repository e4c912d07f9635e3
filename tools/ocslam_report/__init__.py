"""ocslam-report: reruns the paper's studies with the ocslam apps and writes a report of them
(docs/report.md). Modules: names (estimators, JSON keys, the paper's tables), stats (paired
comparisons), runner (running the apps), studies, claims (the rules and verdicts), rendering
(the Markdown and report.json), provenance, cli."""
