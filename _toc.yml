format: jb-book
root: book/intro
parts:
  - caption: The paper, reproduced
    chapters:
      - file: book/kinematics
      - file: book/task_vs_joint
      - file: book/interpolation
      - file: book/experiment1
      - file: book/experiment2
      - file: book/experiment3
      - file: book/conclusions
  - caption: Beyond the paper
    chapters:
      - file: book/beyond
      - file: book/minimum_time
        sections:
          - file: book/minimum_time_path
      - file: book/through_waypoints
      - file: book/tool_waypoints
      - file: book/own_robot
      - file: book/real_arms
  - caption: Reference
    chapters:
      - file: book/api
      - file: book/appendix
      - file: book/references
