"""An Eclipse Cyclone DDS relay between argus and a simulated cell, so that argus's whole
node loop runs against a second DDS implementation: every topic argus reads is written to it
by Cyclone (what the cell writes on `/<prefix>_in/<topic>`, republished on `/<topic>`), and
every topic argus writes is read by Cyclone (republished on `/<prefix>_out/<topic>` for the
cell). Arguments: domain, seconds, prefix."""

import sys
import time

from cyclonedds.core import Policy, Qos
from cyclonedds.domain import DomainParticipant
from cyclonedds.pub import DataWriter
from cyclonedds.sub import DataReader
from cyclonedds.topic import Topic

from ros2_types import CameraInfo, CompressedImage, DiagnosticArray, Image, JointState, JointTrajectory

# (topic, type, towards argus)
TOPICS = [
    ("cam0/image_raw", Image, True),
    ("cam1/image_raw/compressed", CompressedImage, True),
    ("cam0/camera_info", CameraInfo, True),
    ("joint_states", JointState, True),
    ("argus/goal", JointState, True),
    ("joint_trajectory_controller/joint_trajectory", JointTrajectory, False),
    ("diagnostics", DiagnosticArray, False),
]


def main():
    domain, seconds, prefix = int(sys.argv[1]), float(sys.argv[2]), sys.argv[3]
    qos = Qos(
        Policy.Reliability.Reliable(max_blocking_time=1_000_000_000),
        Policy.Durability.Volatile,
        Policy.History.KeepLast(8),
    )
    dp = DomainParticipant(domain)
    pairs = []
    for topic, t, inward in TOPICS:
        source, sink = (f"{prefix}_in/{topic}", topic) if inward else (topic, f"{prefix}_out/{topic}")
        reader = DataReader(dp, Topic(dp, f"rt/{source}", t, qos=qos), qos=qos)
        writer = DataWriter(dp, Topic(dp, f"rt/{sink}", t, qos=qos), qos=qos)
        pairs.append((reader, writer, t))
    print("ready", flush=True)
    end = time.time() + seconds
    while time.time() < end:
        moved = 0
        for reader, writer, t in pairs:
            for sample in reader.take(N=16):
                # A writer that went away leaves an invalid sample (no data): not relayed.
                if isinstance(sample, t):
                    writer.write(sample)
                    moved += 1
        if moved == 0:
            time.sleep(0.0005)


if __name__ == "__main__":
    main()
