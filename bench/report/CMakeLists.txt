# bench/report: results.json, report.md and the figures (Cairo PNG).
