<?xml version="1.0" encoding="UTF-8"?>
<!-- Opt-in profile for a mission whose robots and twin run on different hosts of a real network.
     Never the default. Edit the two addresses below: this host's interface address (the only
     interface DDS may use) and the peers to discover (each robot/twin host, or a Discovery Server).
     Use it with:  SWARMTWIN_DDS_PROFILE=config/dds/fastdds-network.xml swarmtwin-twin ...
     Discovery stays unicast (no multicast): list every peer host in initialPeersList. -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>swarmtwin_udp_network</transport_id>
        <type>UDPv4</type>
        <interfaceWhiteList>
          <address>198.51.100.10</address>   <!-- this host's mission-network address -->
        </interfaceWhiteList>
        <sendBufferSize>4194304</sendBufferSize>
        <receiveBufferSize>4194304</receiveBufferSize>
        <maxInitialPeersRange>32</maxInitialPeersRange>
      </transport_descriptor>
    </transport_descriptors>

    <participant profile_name="swarmtwin_participant" is_default_profile="true">
      <rtps>
        <userTransports>
          <transport_id>swarmtwin_udp_network</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
        <builtin>
          <metatrafficUnicastLocatorList>
            <locator><udpv4><address>198.51.100.10</address></udpv4></locator>
          </metatrafficUnicastLocatorList>
          <initialPeersList>
            <locator><udpv4><address>198.51.100.11</address></udpv4></locator>  <!-- a peer host -->
          </initialPeersList>
        </builtin>
      </rtps>
    </participant>
  </profiles>
</dds>
