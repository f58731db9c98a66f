<?xml version="1.0" encoding="UTF-8"?>
<!--
  Fast DDS 2.14 (ROS 2 Jazzy) participant profile for camera-sized samples on one host.

  Fast DDS's defaults lose best-effort 640x480 images under CPU contention: the shared-memory
  segment each participant sends from is 0.5 MiB, i.e. half an rgb8 frame of 64 KiB
  fragments in flight, and a receiver that falls behind by that much (a busy 2-core machine)
  makes the sender drop samples. This profile gives every participant a 32 MiB segment (~20 RGB-D frame pairs), a
  deep port queue and large UDP socket buffers. Use it for EVERY process of a run (camera,
  detector, recorder, ...): FASTRTPS_DEFAULT_PROFILES_FILE=<this file>.

  Participants announce themselves every 0.25 s instead of Fast DDS's 3 s: a participant
  does not answer a newcomer's announcements, so a process started after its initial
  burst (5 x 0.1 s) was found by the newcomer only at its next periodic announcement.
  Measured: a subscriber started 0.7-1.5 s after a publisher got its first sample 2.4-3.2 s
  after starting (0.4-0.6 s with this profile); a lockstep executor waited that long for
  the simulator's /clock, half the wall time of a mission.
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>fmp_shm</transport_id>
        <type>SHM</type>
        <segment_size>33554432</segment_size>
        <port_queue_capacity>8192</port_queue_capacity>
      </transport_descriptor>
      <transport_descriptor>
        <transport_id>fmp_udp</transport_id>
        <type>UDPv4</type>
        <sendBufferSize>8388608</sendBufferSize>
        <receiveBufferSize>8388608</receiveBufferSize>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="fmp_large_data" is_default_profile="true">
      <rtps>
        <builtin>
          <discovery_config>
            <leaseAnnouncement>
              <sec>0</sec>
              <nanosec>250000000</nanosec>
            </leaseAnnouncement>
          </discovery_config>
        </builtin>
        <userTransports>
          <transport_id>fmp_shm</transport_id>
          <transport_id>fmp_udp</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
      </rtps>
    </participant>
  </profiles>
</dds>
