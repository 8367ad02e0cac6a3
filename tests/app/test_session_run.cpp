// (filled in by the issue-25 work)
