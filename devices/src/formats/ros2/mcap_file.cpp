// Being moved here from mcap_source.cpp (issue 26).
