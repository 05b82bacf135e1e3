#!/usr/bin/env python3
"""Writes one Fast DDS profile file per host of the multi-host test bed, generated from
config/dds/fastdds-network.xml.

  make_profiles.py --network config/dds/fastdds-network.xml --hosts N --peers-range R --out DIR

DIR/hK/fastdds.xml holds, for host K at 198.51.100.(10+K):
  swarmtwin_participant  the template's participant (the default profile): K's address in the UDP
                         whitelist and the metatraffic locator, every host of the bed in
                         initialPeersList, maxInitialPeersRange R (participant slots probed per host)
  swarmtwin_ds_client    the same transport, discovery by the Discovery Server (CLIENT): the server
                         on host 0 and, with 2 hosts or more, the backup server on host 1, both at
                         UDP port 11811; no initial peers (SWARMTWIN_DISCOVERY=ds picks it)
  swarmtwin_ds_server    host 0 only: the SERVER with id 0 (GUID prefix 44.53.00.5f...), linked to the
                         backup
  swarmtwin_ds_backup    host 1 only: a BACKUP server with id 1 (it keeps its discovery database in a
                         file of its working directory and restores it when restarted), linked to 0
Discovery stays unicast everywhere: no profile has a multicast locator.
"""
import argparse
import copy
import os
import sys
import xml.etree.ElementTree as ET

NS = "http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles"
TEMPLATE_ADDRESS = "198.51.100.10"
SERVER_PORT = 11811


def q(tag):
    return "{%s}%s" % (NS, tag)


def address(k):
    return "198.51.100.%d" % (10 + k)


def server_prefix(server_id):
    # The GUID prefix `fastdds discovery -i ID` uses, so CLI-started servers are interchangeable.
    return "44.53.%02x.5f.45.50.52.4f.53.49.4d.41" % server_id


def sub(parent, tag, text=None):
    e = ET.SubElement(parent, q(tag))
    if text is not None:
        e.text = str(text)
    return e


def locator_list(parent, tag, addr, port=None):
    lst = sub(parent, tag)
    udp = sub(sub(lst, "locator"), "udpv4")
    sub(udp, "address", addr)
    if port is not None:
        sub(udp, "port", port)
    return lst


def require(element, path, what):
    found = element.find(path)
    if found is None:
        sys.exit("make_profiles.py: %s: the template has no %s" % (what, path.replace("{%s}" % NS, "")))
    return found


def replace_child(parent, tag, new):
    old = parent.find(q(tag))
    if old is not None:
        parent.remove(old)
    if new is not None:
        parent.append(new)


def discovery_config(builtin, protocol, servers):
    dc = builtin.find(q("discovery_config"))
    if dc is None:
        dc = sub(builtin, "discovery_config")
    for tag in ("discoveryProtocol", "discoveryServersList"):
        replace_child(dc, tag, None)
    dc.insert(0, ET.Element(q("discoveryProtocol")))
    dc[0].text = protocol
    if servers:
        lst = ET.Element(q("discoveryServersList"))
        for server_id, host in servers:
            rs = sub(lst, "RemoteServer")
            rs.set("prefix", server_prefix(server_id))
            locator_list(rs, "metatrafficUnicastLocatorList", address(host), SERVER_PORT)
        dc.insert(1, lst)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--network", required=True)
    ap.add_argument("--hosts", type=int, required=True)
    ap.add_argument("--peers-range", type=int, default=32)
    ap.add_argument("--out", required=True)
    a = ap.parse_args()
    ET.register_namespace("", NS)
    template = ET.parse(a.network).getroot()
    servers = [(0, 0)] + ([(1, 1)] if a.hosts > 1 else [])
    for k in range(a.hosts):
        root = copy.deepcopy(template)
        profiles = require(root, q("profiles"), a.network)
        udp = require(profiles, "%s/%s" % (q("transport_descriptors"), q("transport_descriptor")), a.network)
        wl = require(udp, q("interfaceWhiteList"), a.network)
        for e in list(wl):
            wl.remove(e)
        sub(wl, "address", address(k))
        replace_child(udp, "maxInitialPeersRange", ET.Element(q("maxInitialPeersRange")))
        udp.find(q("maxInitialPeersRange")).text = str(a.peers_range)

        simple = require(profiles, q("participant"), a.network)
        rtps = require(simple, q("rtps"), a.network)
        builtin = require(rtps, q("builtin"), a.network)
        replace_child(builtin, "metatrafficUnicastLocatorList", None)
        builtin.insert(0, locator_list(ET.Element("x"), "metatrafficUnicastLocatorList", address(k)))
        peers = ET.Element(q("initialPeersList"))
        for h in range(a.hosts):
            udp4 = sub(sub(peers, "locator"), "udpv4")
            sub(udp4, "address", address(h))
        replace_child(builtin, "initialPeersList", peers)

        client = copy.deepcopy(simple)
        client.set("profile_name", "swarmtwin_ds_client")
        client.attrib.pop("is_default_profile", None)
        cb = client.find("%s/%s" % (q("rtps"), q("builtin")))
        replace_child(cb, "initialPeersList", None)
        discovery_config(cb, "CLIENT", servers)
        profiles.append(client)

        for server_id, host in servers:
            if host != k:
                continue
            server = copy.deepcopy(simple)
            server.set("profile_name", "swarmtwin_ds_server" if server_id == 0 else "swarmtwin_ds_backup")
            server.attrib.pop("is_default_profile", None)
            srtps = server.find(q("rtps"))
            prefix = ET.Element(q("prefix"))
            prefix.text = server_prefix(server_id)
            srtps.insert(0, prefix)
            sb = srtps.find(q("builtin"))
            replace_child(sb, "initialPeersList", None)
            replace_child(sb, "metatrafficUnicastLocatorList", None)
            sb.insert(0, locator_list(ET.Element("x"), "metatrafficUnicastLocatorList", address(k), SERVER_PORT))
            discovery_config(sb, "SERVER" if server_id == 0 else "BACKUP",
                             [s for s in servers if s[0] != server_id])
            profiles.append(server)

        os.makedirs(os.path.join(a.out, "h%d" % k), exist_ok=True)
        ET.ElementTree(root).write(os.path.join(a.out, "h%d" % k, "fastdds.xml"),
                                   encoding="UTF-8", xml_declaration=True)


if __name__ == "__main__":
    main()
