# Prometheus alerting rules for a swarmtwin mission, over the gateway's /metrics
# (clients/gateway, GatewayCore::MetricsText). The twin decides what is an alarm
# (twin/model/operations.hpp); these rules page on its alarms and on the gateway losing the twin.
# Load with `rule_files: [swarmtwin-alerts.yml]`; tests: swarmtwin-alerts.test.yml
# (`promtool test rules swarmtwin-alerts.test.yml`, run by the gateway tier).
groups:
  - name: swarmtwin
    rules:
      - alert: SwarmtwinCriticalAlarm
        expr: sum by (kind) (swarmtwin_alarm_active{severity="critical"}) > 0
        for: 0s
        labels:
          severity: critical
        annotations:
          summary: "swarmtwin: {{ $value }} critical {{ $labels.kind }} alarm(s) active"
          description: "The twin raised a critical alarm (robot lost, checkpoints failing, a shard of a sharded twin not heard). Acknowledge it with `swarmtwin alarms ack ID` or on the dashboard."
      - alert: SwarmtwinWarningAlarm
        expr: sum by (kind) (swarmtwin_alarm_active{severity="warning"}) > 0
        for: 1m
        labels:
          severity: warning
        annotations:
          summary: "swarmtwin: {{ $labels.kind }} alarm active for 1 minute"
          description: "A warning alarm of the twin (a robot stuck, records rejected fast) held for a minute."
      - alert: SwarmtwinCoverageStalled
        expr: sum(swarmtwin_alarm_active{kind="coverage_stalled"}) > 0
        for: 5m
        labels:
          severity: watch
        annotations:
          summary: "swarmtwin: coverage has not risen for 5 minutes past the twin's stall alarm"
      - alert: SwarmtwinUnacknowledgedAlarms
        expr: swarmtwin_alarms_unacknowledged > 0
        for: 15m
        labels:
          severity: warning
        annotations:
          summary: "swarmtwin: {{ $value }} alarm(s) not acknowledged for 15 minutes"
      - alert: SwarmtwinTwinDown
        expr: swarmtwin_twin_up == 0
        for: 30s
        labels:
          severity: critical
        annotations:
          summary: "swarmtwin: the gateway has had no answer from the twin for 30 s"
