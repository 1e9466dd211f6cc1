<?xml version="1.0" encoding="UTF-8" ?>
<!--
  hx DDS profiles (Fast DDS 2.9). Loaded by every hx node and tool
  (components/core: hx::Participant), and usable by third-party Fast DDS
  clients through FASTRTPS_DEFAULT_PROFILES_FILE=config/dds/hx_profiles.xml.

  Participant profiles:
    hx_loopback      (default) single host: shared memory + UDP on 127.0.0.1,
                     unicast discovery through the initial peer 127.0.0.1,
                     no multicast. Every test uses it.
    hx_udp_loopback  UDP on 127.0.0.1 only (no shared memory); for the latency
                     benchmark's UDP case.
    (several machines: a lab file generates each host's profiles, with these
    endpoint profiles and participant profiles hx_lab / hx_lab_observer;
    hx deploy profiles, docs/deployment.md.)

  Endpoint QoS profiles (same names for data_writer and data_reader):
    control_fast  1 kHz control topics: best effort, keep last 1, volatile,
                  data-sharing when both ends are on this host.
    control_slow  the glove's topics (100 Hz sim, 30 Hz where a lab limits
                  the lookup): reliable, keep last 1, volatile.
  No DDS deadline or liveliness lease: hx's readers watch the deadline
  themselves (control_fast 2 ms = 2 periods, control_slow 100 ms = 3 periods
  at 30 Hz, 10 at 100 Hz: components/core, hx/core/deadline_watch.h). In
  Fast DDS 2.9 a deadline or a lease restarts a timer on every sample at
  each end, and each restart wakes the participant's event thread: at 1 kHz
  that was a quarter of a round trip (docs/performance.md, "The hop"). A
  third-party reader may ask for a deadline; it will not match these
  writers (they offer none).
    latched       on-change state (tables, scene info): reliable, transient
                  local, keep last 1; late joiners get the last sample.
    diagnostics   1 Hz ComponentStatus: reliable, transient local, keep last 4
                  per writer, so `hx status` sees every node at once.
  The names are also listed in components/core (kQosProfiles); a test checks
  that the two agree.
-->
<profiles xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <transport_descriptors>
    <transport_descriptor>
      <transport_id>hx_udp_loopback</transport_id>
      <type>UDPv4</type>
      <interfaceWhiteList><address>127.0.0.1</address></interfaceWhiteList>
      <maxInitialPeersRange>32</maxInitialPeersRange>
    </transport_descriptor>
    <transport_descriptor>
      <transport_id>hx_shm</transport_id>
      <type>SHM</type>
      <segment_size>4194304</segment_size>
      <maxInitialPeersRange>32</maxInitialPeersRange>
    </transport_descriptor>
  </transport_descriptors>

  <participant profile_name="hx_loopback" is_default_profile="true">
    <rtps>
      <userTransports>
        <transport_id>hx_shm</transport_id>
        <transport_id>hx_udp_loopback</transport_id>
      </userTransports>
      <useBuiltinTransports>false</useBuiltinTransports>
      <builtin>
        <metatrafficUnicastLocatorList>
          <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
        </metatrafficUnicastLocatorList>
        <initialPeersList>
          <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
        </initialPeersList>
        <discovery_config>
          <!-- Tools join for a few seconds: announce often at first so that
               they are discovered in well under a second. -->
          <initialAnnouncements>
            <count>20</count>
            <period><sec>0</sec><nanosec>100000000</nanosec></period>
          </initialAnnouncements>
          <leaseDuration><sec>10</sec></leaseDuration>
          <leaseAnnouncement><sec>1</sec></leaseAnnouncement>
        </discovery_config>
      </builtin>
    </rtps>
  </participant>

  <participant profile_name="hx_udp_loopback">
    <rtps>
      <userTransports>
        <transport_id>hx_udp_loopback</transport_id>
      </userTransports>
      <useBuiltinTransports>false</useBuiltinTransports>
      <builtin>
        <metatrafficUnicastLocatorList>
          <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
        </metatrafficUnicastLocatorList>
        <initialPeersList>
          <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
        </initialPeersList>
        <discovery_config>
          <!-- Tools join for a few seconds: announce often at first so that
               they are discovered in well under a second. -->
          <initialAnnouncements>
            <count>20</count>
            <period><sec>0</sec><nanosec>100000000</nanosec></period>
          </initialAnnouncements>
          <leaseDuration><sec>10</sec></leaseDuration>
          <leaseAnnouncement><sec>1</sec></leaseAnnouncement>
        </discovery_config>
      </builtin>
    </rtps>
  </participant>

  <!-- ===================== endpoint QoS: writers ===================== -->
  <data_writer profile_name="control_fast">
    <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
    <qos>
      <reliability><kind>BEST_EFFORT</kind></reliability>
      <durability><kind>VOLATILE</kind></durability>
      <data_sharing><kind>AUTOMATIC</kind></data_sharing>
      <publishMode><kind>SYNCHRONOUS</kind></publishMode>
    </qos>
    <historyMemoryPolicy>PREALLOCATED</historyMemoryPolicy>
  </data_writer>

  <data_writer profile_name="control_slow">
    <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
    <qos>
      <reliability><kind>RELIABLE</kind></reliability>
      <durability><kind>VOLATILE</kind></durability>
      <data_sharing><kind>AUTOMATIC</kind></data_sharing>
    </qos>
    <historyMemoryPolicy>PREALLOCATED</historyMemoryPolicy>
  </data_writer>

  <data_writer profile_name="latched">
    <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
    <qos>
      <reliability><kind>RELIABLE</kind></reliability>
      <durability><kind>TRANSIENT_LOCAL</kind></durability>
      <data_sharing><kind>AUTOMATIC</kind></data_sharing>
    </qos>
    <historyMemoryPolicy>PREALLOCATED</historyMemoryPolicy>
  </data_writer>

  <data_writer profile_name="diagnostics">
    <topic><historyQos><kind>KEEP_LAST</kind><depth>4</depth></historyQos></topic>
    <qos>
      <reliability><kind>RELIABLE</kind></reliability>
      <durability><kind>TRANSIENT_LOCAL</kind></durability>
    </qos>
    <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
  </data_writer>

  <!-- ===================== endpoint QoS: readers ===================== -->
  <data_reader profile_name="control_fast">
    <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
    <qos>
      <reliability><kind>BEST_EFFORT</kind></reliability>
      <durability><kind>VOLATILE</kind></durability>
      <data_sharing><kind>AUTOMATIC</kind></data_sharing>
    </qos>
    <historyMemoryPolicy>PREALLOCATED</historyMemoryPolicy>
  </data_reader>

  <data_reader profile_name="control_slow">
    <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
    <qos>
      <reliability><kind>RELIABLE</kind></reliability>
      <durability><kind>VOLATILE</kind></durability>
      <data_sharing><kind>AUTOMATIC</kind></data_sharing>
    </qos>
    <historyMemoryPolicy>PREALLOCATED</historyMemoryPolicy>
  </data_reader>

  <data_reader profile_name="latched">
    <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
    <qos>
      <reliability><kind>RELIABLE</kind></reliability>
      <durability><kind>TRANSIENT_LOCAL</kind></durability>
      <data_sharing><kind>AUTOMATIC</kind></data_sharing>
    </qos>
    <historyMemoryPolicy>PREALLOCATED</historyMemoryPolicy>
  </data_reader>

  <data_reader profile_name="diagnostics">
    <topic><historyQos><kind>KEEP_LAST</kind><depth>4</depth></historyQos></topic>
    <qos>
      <reliability><kind>RELIABLE</kind></reliability>
      <durability><kind>TRANSIENT_LOCAL</kind></durability>
    </qos>
    <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
  </data_reader>
</profiles>
