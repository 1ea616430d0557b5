"""An Eclipse Cyclone DDS peer for argus's interoperability test: it reads each ROS 2 message
type argus writes on `echo_in/<kind>` and writes it back unchanged on `echo_out/<kind>`
(ROS 2 topic and type naming: `rt/...`, `pkg::msg::dds_::Type_`), for `seconds` seconds."""

import sys
import time
from dataclasses import dataclass

import cyclonedds.idl.annotations as annotate
from cyclonedds.core import Qos, Policy
from cyclonedds.domain import DomainParticipant
from cyclonedds.idl import IdlStruct
from cyclonedds.idl.types import array, float64, int32, sequence, uint8, uint32
from cyclonedds.pub import DataWriter
from cyclonedds.sub import DataReader
from cyclonedds.topic import Topic


@dataclass
@annotate.final
class Time(IdlStruct, typename="builtin_interfaces::msg::dds_::Time_"):
    sec: int32
    nanosec: uint32


@dataclass
@annotate.final
class Duration(IdlStruct, typename="builtin_interfaces::msg::dds_::Duration_"):
    sec: int32
    nanosec: uint32


@dataclass
@annotate.final
class Header(IdlStruct, typename="std_msgs::msg::dds_::Header_"):
    stamp: Time
    frame_id: str


@dataclass
@annotate.final
class JointState(IdlStruct, typename="sensor_msgs::msg::dds_::JointState_"):
    header: Header
    name: sequence[str]
    position: sequence[float64]
    velocity: sequence[float64]
    effort: sequence[float64]


@dataclass
@annotate.final
class JointTrajectoryPoint(IdlStruct, typename="trajectory_msgs::msg::dds_::JointTrajectoryPoint_"):
    positions: sequence[float64]
    velocities: sequence[float64]
    accelerations: sequence[float64]
    effort: sequence[float64]
    time_from_start: Duration


@dataclass
@annotate.final
class JointTrajectory(IdlStruct, typename="trajectory_msgs::msg::dds_::JointTrajectory_"):
    header: Header
    joint_names: sequence[str]
    points: sequence[JointTrajectoryPoint]


@dataclass
@annotate.final
class Image(IdlStruct, typename="sensor_msgs::msg::dds_::Image_"):
    header: Header
    height: uint32
    width: uint32
    encoding: str
    is_bigendian: uint8
    step: uint32
    data: sequence[uint8]


@dataclass
@annotate.final
class RegionOfInterest(IdlStruct, typename="sensor_msgs::msg::dds_::RegionOfInterest_"):
    x_offset: uint32
    y_offset: uint32
    height: uint32
    width: uint32
    do_rectify: bool


@dataclass
@annotate.final
class CameraInfo(IdlStruct, typename="sensor_msgs::msg::dds_::CameraInfo_"):
    header: Header
    height: uint32
    width: uint32
    distortion_model: str
    d: sequence[float64]
    k: array[float64, 9]
    r: array[float64, 9]
    p: array[float64, 12]
    binning_x: uint32
    binning_y: uint32
    roi: RegionOfInterest


KINDS = {
    "joint_states": JointState,
    "joint_trajectory": JointTrajectory,
    "image": Image,
    "camera_info": CameraInfo,
}


def main():
    domain, seconds = int(sys.argv[1]), float(sys.argv[2])
    qos = Qos(
        Policy.Reliability.Reliable(max_blocking_time=1_000_000_000),
        Policy.Durability.Volatile,
        Policy.History.KeepLast(8),
    )
    dp = DomainParticipant(domain)
    pairs = []
    for kind, t in KINDS.items():
        reader = DataReader(dp, Topic(dp, f"rt/echo_in/{kind}", t, qos=qos), qos=qos)
        writer = DataWriter(dp, Topic(dp, f"rt/echo_out/{kind}", t, qos=qos), qos=qos)
        pairs.append((reader, writer, t))
    print("ready", flush=True)
    end = time.time() + seconds
    while time.time() < end:
        for reader, writer, t in pairs:
            for sample in reader.take(N=16):
                # A writer that went away leaves an invalid sample (no data): not echoed.
                if isinstance(sample, t):
                    writer.write(sample)
        time.sleep(0.002)


if __name__ == "__main__":
    main()
