// Being moved here from rosbag2_source.cpp (issue 26).
