<?xml version="1.0" encoding="UTF-8" ?>
<!--
  hx multi-host profile: the named place for deployments across lab machines.
  Not implemented yet (a later issue): a Fast DDS discovery server
  (`fastdds discovery -i 0 -l <server address> -p 11811`) on one lab machine,
  and a participant profile "hx_multihost" whose <discovery_config> uses
  <discoveryProtocol>CLIENT</discoveryProtocol> with that server's locator,
  UDP on the lab interface plus shared memory between processes of one host.
  Tests of it must run in network namespaces that the test creates itself
  (ip netns + veth); never on a real network from CI.
  Until then every deployment uses hx_profiles.xml (hx_loopback: one host).
-->
<profiles xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
</profiles>
