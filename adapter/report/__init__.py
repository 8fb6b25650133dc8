"""The design-review report: a document model rendered to self-contained HTML and Markdown."""
