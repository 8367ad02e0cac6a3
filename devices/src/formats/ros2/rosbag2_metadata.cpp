// Being written (issue 26).
