"""Rendering: tables, figures and Markdown built from the data files of a run.

Nothing here computes a result; a change of wording or layout reruns only the report jobs.
"""
