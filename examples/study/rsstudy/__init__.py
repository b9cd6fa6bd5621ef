"""rectsample-study: the memo's comparison framework (Pekelis & Hery 2014) as a tool (issue 6)."""
