#!/usr/bin/python3
"""Writes an inswb CSV (t, gx..gz [rad/s], ax..az [m/s^2], FRD body axes) as a ROS 1 bag of
sensor_msgs/Imu through ROS's own python3-rosbag: REP-103 axes (FRD -> FLU: y and z negated),
header.stamp from the time column (t0 offset added), record time = stamp + 1 ms.

usage: csv_to_rosbag.py CSV BAG [--topic /imu] [--compression none|bz2|lz4] [--zero-stamps]
       [--extra-topic /imu2] [--t0 1700000000] [--temp-topic /imu/temperature]

--temp-topic: a sensor_msgs/Temperature topic at 1 Hz from t0 on, 20 + 0.5 N degC at t0 + N s.
"""
import argparse
import csv

import rosbag
import rospy
from sensor_msgs.msg import Imu, Temperature
from std_msgs.msg import String


def main():
    p = argparse.ArgumentParser()
    p.add_argument("csv")
    p.add_argument("bag")
    p.add_argument("--topic", default="/imu")
    p.add_argument("--compression", default="none")
    p.add_argument("--zero-stamps", action="store_true")
    p.add_argument("--extra-topic", default="")
    p.add_argument("--t0", type=int, default=1700000000)
    p.add_argument("--temp-topic", default="")
    a = p.parse_args()
    with open(a.csv) as f, rosbag.Bag(a.bag, "w", compression=a.compression) as bag:
        rows = (r for r in f if r.strip() and not r.startswith("#"))
        reader = csv.reader(rows)
        names = [h.split("[")[0].strip() for h in next(reader)]
        bag.write("/notes", String(data="written by inswb's tests"), rospy.Time(a.t0, 0))
        for k, values in enumerate(reader):
            r = dict(zip(names, values))
            sec, _, frac = r["t"].partition(".")
            ns = int(sec) * 10**9 + int((frac + "000000000")[:9]) if not sec.startswith("-") else None
            stamp = rospy.Time(a.t0) + rospy.Duration(nsecs=ns)
            m = Imu()
            m.header.seq = k
            m.header.frame_id = "imu_link"
            if not a.zero_stamps:
                m.header.stamp = stamp
            m.angular_velocity.x = float(r["gx"])
            m.angular_velocity.y = -float(r["gy"])
            m.angular_velocity.z = -float(r["gz"])
            m.linear_acceleration.x = float(r["ax"])
            m.linear_acceleration.y = -float(r["ay"])
            m.linear_acceleration.z = -float(r["az"])
            m.orientation_covariance[0] = -1.0   # no orientation, as REP-145 says
            record = stamp + rospy.Duration(nsecs=1000000)
            bag.write(a.topic, m, record)
            if a.extra_topic:
                bag.write(a.extra_topic, m, record)
            if a.temp_topic and ns is not None and ns % 10**9 == 0:
                t = Temperature()
                t.header.stamp = stamp
                t.header.frame_id = "imu_link"
                t.temperature = 20.0 + 0.5 * (ns // 10**9)
                t.variance = 0.01
                bag.write(a.temp_topic, t, record)


if __name__ == "__main__":
    main()
