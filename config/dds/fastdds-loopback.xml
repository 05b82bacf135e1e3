<?xml version="1.0" encoding="UTF-8"?>
<!-- swarmtwin's default Fast DDS profile: every participant talks over shared memory and UDPv4 on
     127.0.0.1 only. Discovery is unicast to 127.0.0.1 (no multicast is ever sent), so nothing of this
     project leaves the host unless a user picks another profile on purpose (see fastdds-network.xml). -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>swarmtwin_udp_loopback</transport_id>
        <type>UDPv4</type>
        <interfaceWhiteList>
          <address>127.0.0.1</address>
        </interfaceWhiteList>
        <!-- Large socket buffers: reliable bursts of sample batches otherwise overflow the receiver. -->
        <sendBufferSize>4194304</sendBufferSize>
        <receiveBufferSize>4194304</receiveBufferSize>
        <!-- Unicast discovery probes this many participant slots per peer address. -->
        <maxInitialPeersRange>32</maxInitialPeersRange>
      </transport_descriptor>
      <transport_descriptor>
        <transport_id>swarmtwin_shm</transport_id>
        <type>SHM</type>
        <segment_size>8388608</segment_size>
        <port_queue_capacity>2048</port_queue_capacity>
      </transport_descriptor>
    </transport_descriptors>

    <participant profile_name="swarmtwin_participant" is_default_profile="true">
      <rtps>
        <userTransports>
          <transport_id>swarmtwin_shm</transport_id>
          <transport_id>swarmtwin_udp_loopback</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
        <builtin>
          <metatrafficUnicastLocatorList>
            <locator>
              <udpv4>
                <address>127.0.0.1</address>
              </udpv4>
            </locator>
          </metatrafficUnicastLocatorList>
          <initialPeersList>
            <locator>
              <udpv4>
                <address>127.0.0.1</address>
              </udpv4>
            </locator>
          </initialPeersList>
          <discovery_config>
            <leaseDuration>
              <sec>10</sec>
            </leaseDuration>
            <leaseAnnouncement>
              <sec>2</sec>
            </leaseAnnouncement>
          </discovery_config>
        </builtin>
        <!-- No defaultUnicastLocatorList: user data then gets a locator of each transport, so
             participants on this host exchange data over shared memory, and the UDP locator (on
             127.0.0.1 only, by the whitelist) serves vendors without Fast DDS's SHM. -->
      </rtps>
    </participant>
  </profiles>
</dds>
