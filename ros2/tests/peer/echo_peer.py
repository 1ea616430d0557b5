"""An Eclipse Cyclone DDS peer for argus's interoperability test: it reads each ROS 2 message
type argus writes on `echo_in/<kind>` and writes it back unchanged on `echo_out/<kind>`
(ROS 2 topic and type naming: `rt/...`, `pkg::msg::dds_::Type_`), for `seconds` seconds."""

import sys

from cyclonedds.domain import DomainParticipant
from cyclonedds.pub import DataWriter
from cyclonedds.sub import DataReader
from cyclonedds.topic import Topic

from ros2_types import (
    CameraInfo,
    CompressedImage,
    DiagnosticArray,
    Image,
    JointState,
    JointTrajectory,
    String,
    TFMessage,
    forward,
    qos,
)

KINDS = {
    "joint_states": JointState,
    "joint_trajectory": JointTrajectory,
    "image": Image,
    "camera_info": CameraInfo,
    "compressed_image": CompressedImage,
    "diagnostics": DiagnosticArray,
    "string": String,
    "tf": TFMessage,
}


def main():
    domain, seconds = int(sys.argv[1]), float(sys.argv[2])
    q = qos()
    dp = DomainParticipant(domain)
    pairs = []
    for kind, t in KINDS.items():
        reader = DataReader(dp, Topic(dp, f"rt/echo_in/{kind}", t, qos=q), qos=q)
        writer = DataWriter(dp, Topic(dp, f"rt/echo_out/{kind}", t, qos=q), qos=q)
        pairs.append((reader, writer, t))
    print("ready", flush=True)
    forward(pairs, seconds)


if __name__ == "__main__":
    main()
