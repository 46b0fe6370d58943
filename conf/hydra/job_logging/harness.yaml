# A job's log: <output dir>/app.log holds the job's line (what ran, its status and headline metrics, or its
# error) and whatever the plugins log; it is made only when something is logged (delay). Warnings and errors
# plugins log are shown on stderr too; the job line itself is printed by the harness.
version: 1
formatters:
  simple:
    format: '[%(asctime)s][%(name)s][%(levelname)s] - %(message)s'
handlers:
  console:
    class: logging.StreamHandler
    formatter: simple
    stream: ext://sys.stderr
    level: WARNING
  file:
    class: logging.FileHandler
    formatter: simple
    filename: ${hydra.runtime.output_dir}/${hydra.job.name}.log
    delay: true
root:
  level: INFO
  handlers: [console, file]
disable_existing_loggers: false
