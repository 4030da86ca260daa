"""Library of tools/report.py (see docs/report.md)."""
