"""Middleware settings that keep DDS on this machine's loopback: for tests, benchmarks, a desk.

Cyclone DDS (the dds transport) and Fast DDS (rclpy's default middleware, rmw_fastrtps_cpp)
each get their own configuration, both UDP on 127.0.0.1 only, so nodes of either vendor find
each other there and nothing is sent on another interface.
"""

from __future__ import annotations

from pathlib import Path

CYCLONEDDS_URI = (
    "<CycloneDDS><Domain><General><Interfaces>"
    '<NetworkInterface address="127.0.0.1" multicast="true"/>'
    "</Interfaces></General></Domain></CycloneDDS>"
)
# Fast DDS's own shared-memory transport is left out with the other built-in ones: every
# participant then talks UDP over loopback, like Cyclone, and benchmarks compare like with like.
FASTDDS_PROFILE = """<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>loopback_udp</transport_id>
        <type>UDPv4</type>
        <interfaceWhiteList><address>127.0.0.1</address></interfaceWhiteList>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="f1exp_loopback" is_default_profile="true">
      <rtps>
        <userTransports><transport_id>loopback_udp</transport_id></userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
      </rtps>
    </participant>
  </profiles>
</dds>
"""


def loopback_env(folder: Path) -> dict[str, str]:
    """Environment variables for both vendors; Fast DDS's profile is written into `folder`."""
    profile = Path(folder) / "fastdds_loopback.xml"
    profile.write_text(FASTDDS_PROFILE)
    return {
        "CYCLONEDDS_URI": CYCLONEDDS_URI,
        "FASTRTPS_DEFAULT_PROFILES_FILE": str(profile),  # Humble's name, still read by Jazzy
        "FASTDDS_DEFAULT_PROFILES_FILE": str(profile),
        "RMW_IMPLEMENTATION": "rmw_fastrtps_cpp",
    }
