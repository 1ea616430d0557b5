"""An Eclipse Cyclone DDS peer for argus's interoperability test: it reads each ROS 2 message
type argus writes on `echo_in/<kind>` and writes it back unchanged on `echo_out/<kind>`
(ROS 2 topic and type naming: `rt/...`, `pkg::msg::dds_::Type_`), for `seconds` seconds."""

import sys
import time

from cyclonedds.core import Qos, Policy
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
