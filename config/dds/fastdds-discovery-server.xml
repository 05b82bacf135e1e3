<?xml version="1.0" encoding="UTF-8"?>
<!-- Fast DDS Discovery Server on one host, loopback only (the same transports as fastdds-loopback.xml).
     SWARMTWIN_DISCOVERY=ds makes every swarmtwin program a CLIENT of the two servers below (when
     SWARMTWIN_DDS_PROFILE names no other file); start the servers first:
       fastdds discovery -x swarmtwin_ds_server@config/dds/fastdds-discovery-server.xml
       fastdds discovery -x swarmtwin_ds_backup@config/dds/fastdds-discovery-server.xml
     The server (id 0, UDP 127.0.0.1:11811) and the backup (id 1, 127.0.0.1:11812) are linked to each
     other; a client knows both, so either one keeps discovery going while the other restarts. The
     BACKUP server also keeps its discovery database in a file of its working directory and reloads it
     when restarted. Clients exchange discovery data with the servers only (no multicast, no peer
     probing), and a client learns only the participants whose endpoints match its own.
     Fast DDS 2.9.1 has no secure Discovery Server (it came in 2.10): with DDS Security, missions keep
     simple discovery with unicast peers (fastdds-secure.xml). Cyclone DDS does not speak the
     Discovery Server protocol. For several hosts, tests/multihost/make_profiles.py writes the
     same profiles per host from fastdds-network.xml. -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>swarmtwin_ds_udp_loopback</transport_id>
        <type>UDPv4</type>
        <interfaceWhiteList>
          <address>127.0.0.1</address>
        </interfaceWhiteList>
        <sendBufferSize>4194304</sendBufferSize>
        <receiveBufferSize>4194304</receiveBufferSize>
      </transport_descriptor>
      <transport_descriptor>
        <transport_id>swarmtwin_ds_shm</transport_id>
        <type>SHM</type>
        <segment_size>8388608</segment_size>
        <port_queue_capacity>2048</port_queue_capacity>
      </transport_descriptor>
    </transport_descriptors>

    <participant profile_name="swarmtwin_ds_client" is_default_profile="true">
      <rtps>
        <userTransports>
          <transport_id>swarmtwin_ds_shm</transport_id>
          <transport_id>swarmtwin_ds_udp_loopback</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
        <builtin>
          <metatrafficUnicastLocatorList>
            <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
          </metatrafficUnicastLocatorList>
          <discovery_config>
            <discoveryProtocol>CLIENT</discoveryProtocol>
            <discoveryServersList>
              <RemoteServer prefix="44.53.00.5f.45.50.52.4f.53.49.4d.41">
                <metatrafficUnicastLocatorList>
                  <locator><udpv4><address>127.0.0.1</address><port>11811</port></udpv4></locator>
                </metatrafficUnicastLocatorList>
              </RemoteServer>
              <RemoteServer prefix="44.53.01.5f.45.50.52.4f.53.49.4d.41">
                <metatrafficUnicastLocatorList>
                  <locator><udpv4><address>127.0.0.1</address><port>11812</port></udpv4></locator>
                </metatrafficUnicastLocatorList>
              </RemoteServer>
            </discoveryServersList>
            <leaseDuration><sec>10</sec></leaseDuration>
            <leaseAnnouncement><sec>2</sec></leaseAnnouncement>
          </discovery_config>
        </builtin>
      </rtps>
    </participant>

    <participant profile_name="swarmtwin_ds_server">
      <rtps>
        <prefix>44.53.00.5f.45.50.52.4f.53.49.4d.41</prefix>
        <userTransports>
          <transport_id>swarmtwin_ds_udp_loopback</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
        <builtin>
          <metatrafficUnicastLocatorList>
            <locator><udpv4><address>127.0.0.1</address><port>11811</port></udpv4></locator>
          </metatrafficUnicastLocatorList>
          <discovery_config>
            <discoveryProtocol>SERVER</discoveryProtocol>
            <discoveryServersList>
              <RemoteServer prefix="44.53.01.5f.45.50.52.4f.53.49.4d.41">
                <metatrafficUnicastLocatorList>
                  <locator><udpv4><address>127.0.0.1</address><port>11812</port></udpv4></locator>
                </metatrafficUnicastLocatorList>
              </RemoteServer>
            </discoveryServersList>
          </discovery_config>
        </builtin>
      </rtps>
    </participant>

    <participant profile_name="swarmtwin_ds_backup">
      <rtps>
        <prefix>44.53.01.5f.45.50.52.4f.53.49.4d.41</prefix>
        <userTransports>
          <transport_id>swarmtwin_ds_udp_loopback</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
        <builtin>
          <metatrafficUnicastLocatorList>
            <locator><udpv4><address>127.0.0.1</address><port>11812</port></udpv4></locator>
          </metatrafficUnicastLocatorList>
          <discovery_config>
            <discoveryProtocol>BACKUP</discoveryProtocol>
            <discoveryServersList>
              <RemoteServer prefix="44.53.00.5f.45.50.52.4f.53.49.4d.41">
                <metatrafficUnicastLocatorList>
                  <locator><udpv4><address>127.0.0.1</address><port>11811</port></udpv4></locator>
                </metatrafficUnicastLocatorList>
              </RemoteServer>
            </discoveryServersList>
          </discovery_config>
        </builtin>
      </rtps>
    </participant>
  </profiles>
</dds>
