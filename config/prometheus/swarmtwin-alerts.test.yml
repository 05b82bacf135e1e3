# promtool test rules swarmtwin-alerts.test.yml: the rules of swarmtwin-alerts.yml on scripted series.
rule_files:
  - swarmtwin-alerts.yml
evaluation_interval: 15s
tests:
  - interval: 15s
    input_series:
      # robot 4 LOST from minute 1 to minute 3, then heard again
      - series: 'swarmtwin_alarm_active{kind="robot_lost",severity="critical"}'
        values: '0 0 0 0 1x8 0x8'
      # shard 1 of a sharded twin not heard from 5m15s to 6m (its watcher, shard 0, raised it)
      - series: 'swarmtwin_alarm_active{kind="shard_not_heard",severity="critical"}'
        values: '0x20 1x3 0x4'
      - series: 'swarmtwin_alarm_active{kind="robot_stuck",severity="warning"}'
        values: '0x4 1x8 0x4'
      - series: 'swarmtwin_alarms_unacknowledged'
        values: '0x4 1x80'
      - series: 'swarmtwin_twin_up'
        values: '1x10 0x4 1x4'
    alert_rule_test:
      - eval_time: 30s
        alertname: SwarmtwinCriticalAlarm
        exp_alerts: []
      - eval_time: 75s
        alertname: SwarmtwinCriticalAlarm
        exp_alerts:
          - exp_labels: {severity: critical, kind: robot_lost}
            exp_annotations:
              summary: "swarmtwin: 1 critical robot_lost alarm(s) active"
              description: "The twin raised a critical alarm (robot lost, checkpoints failing, a shard of a sharded twin not heard). Acknowledge it with `swarmtwin alarms ack ID` or on the dashboard."
      - eval_time: 4m
        alertname: SwarmtwinCriticalAlarm
        exp_alerts: []
      - eval_time: 330s
        alertname: SwarmtwinCriticalAlarm
        exp_alerts:
          - exp_labels: {severity: critical, kind: shard_not_heard}
            exp_annotations:
              summary: "swarmtwin: 1 critical shard_not_heard alarm(s) active"
              description: "The twin raised a critical alarm (robot lost, checkpoints failing, a shard of a sharded twin not heard). Acknowledge it with `swarmtwin alarms ack ID` or on the dashboard."
      - eval_time: 7m
        alertname: SwarmtwinCriticalAlarm
        exp_alerts: []
      # a warning pages only after holding a minute
      - eval_time: 90s
        alertname: SwarmtwinWarningAlarm
        exp_alerts: []
      - eval_time: 135s
        alertname: SwarmtwinWarningAlarm
        exp_alerts:
          - exp_labels: {severity: warning, kind: robot_stuck}
            exp_annotations:
              summary: "swarmtwin: robot_stuck alarm active for 1 minute"
              description: "A warning alarm of the twin (a robot stuck, records rejected fast) held for a minute."
      - eval_time: 10m
        alertname: SwarmtwinUnacknowledgedAlarms
        exp_alerts: []
      - eval_time: 17m
        alertname: SwarmtwinUnacknowledgedAlarms
        exp_alerts:
          - exp_labels: {severity: warning}
            exp_annotations:
              summary: "swarmtwin: 1 alarm(s) not acknowledged for 15 minutes"
      - eval_time: 195s
        alertname: SwarmtwinTwinDown
        exp_alerts:
          - exp_labels: {severity: critical}
            exp_annotations:
              summary: "swarmtwin: the gateway has had no answer from the twin for 30 s"
