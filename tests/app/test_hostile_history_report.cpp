// Filled in by the work on issue 24 (every grade, every rate).
