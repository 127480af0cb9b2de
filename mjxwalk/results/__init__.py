"""A sweep's results: its cases, the store on disk, the tolerance analysis and its summaries, the resource budget."""
