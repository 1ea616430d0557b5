"""An Eclipse Cyclone DDS relay between argus and a simulated cell, so that argus's whole
node loop runs against a second DDS implementation: every topic argus reads is written to it
by Cyclone (what the cell writes on `/<prefix>_in/<topic>`, republished on `/<topic>`), and
every topic argus writes is read by Cyclone (republished on `/<prefix>_out/<topic>` for the
cell). Arguments: domain, seconds, prefix."""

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
    TFMessage,
    forward,
    qos,
)

# (topic, type, towards argus, transient-local as static broadcasters are)
TOPICS = [
    ("cam0/image_raw", Image, True, False),
    ("cam1/image_raw/compressed", CompressedImage, True, False),
    ("cam0/camera_info", CameraInfo, True, False),
    ("joint_states", JointState, True, False),
    ("argus/goal", JointState, True, False),
    ("tf_static", TFMessage, True, True),
    ("joint_trajectory_controller/joint_trajectory", JointTrajectory, False, False),
    ("diagnostics", DiagnosticArray, False, False),
]


def main():
    domain, seconds, prefix = int(sys.argv[1]), float(sys.argv[2]), sys.argv[3]
    dp = DomainParticipant(domain)
    pairs = []
    for topic, t, inward, transient in TOPICS:
        q = qos(transient)
        source, sink = (f"{prefix}_in/{topic}", topic) if inward else (topic, f"{prefix}_out/{topic}")
        reader = DataReader(dp, Topic(dp, f"rt/{source}", t, qos=q), qos=q)
        writer = DataWriter(dp, Topic(dp, f"rt/{sink}", t, qos=q), qos=q)
        pairs.append((reader, writer, t))
    print("ready", flush=True)
    forward(pairs, seconds)


if __name__ == "__main__":
    main()
